/* A ROS 2 subscriber as Cyclone DDS's C API (rmw_cyclonedds's) makes one, for
 * tools/run_ros2_tests.sh: types from Debian's idlc on the DDS IDL of rosidl's
 * (dds_idl.py), the DDS topics rt/hri_intent/events (std_msgs/String) and
 * rt/humans/persons/tracked (hri_msgs/IdsList), reliable and volatile as ROS 2's
 * default, every sample kept. Loopback only: CYCLONEDDS_URI. Domain: ROS_DOMAIN_ID.
 *
 * Prints "ready" once its readers exist, then one line per sample:
 * "events <the String's data>" or "tracked <ids joined by ','>", and ends
 * IDLE_S seconds after the last sample (or after 120 s with none). */
#include <stdio.h>
#include <stdlib.h>

#include "dds/dds.h"
#include "hri_msgs/msg/IdsList.h"
#include "std_msgs/msg/String.h"

#define MAX_SAMPLES 64

int main(void) {
  const char *domain_env = getenv("ROS_DOMAIN_ID"), *idle_env = getenv("IDLE_S");
  dds_domainid_t domain = domain_env ? (dds_domainid_t)atoi(domain_env) : 0;
  double idle_s = idle_env ? atof(idle_env) : 3.0;
  dds_entity_t participant = dds_create_participant(domain, NULL, NULL);
  if (participant < 0) {
    fprintf(stderr, "cyclone_listener: %s\n", dds_strretcode(-participant));
    return 1;
  }
  dds_entity_t events =
      dds_create_topic(participant, &std_msgs_msg_dds__String__desc, "rt/hri_intent/events", NULL, NULL);
  dds_entity_t tracked =
      dds_create_topic(participant, &hri_msgs_msg_dds__IdsList__desc, "rt/humans/persons/tracked", NULL, NULL);
  dds_qos_t* qos = dds_create_qos();
  dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
  dds_qset_durability(qos, DDS_DURABILITY_VOLATILE);
  dds_qset_history(qos, DDS_HISTORY_KEEP_ALL, 0);
  dds_entity_t readers[2] = {dds_create_reader(participant, events, qos, NULL),
                             dds_create_reader(participant, tracked, qos, NULL)};
  dds_delete_qos(qos);
  if (readers[0] < 0 || readers[1] < 0) {
    fprintf(stderr, "cyclone_listener: no reader\n");
    return 1;
  }
  dds_entity_t waitset = dds_create_waitset(participant);
  for (int k = 0; k < 2; k++) {
    dds_entity_t cond = dds_create_readcondition(readers[k], DDS_ANY_STATE);
    dds_waitset_attach(waitset, cond, readers[k]);
  }
  printf("ready\n");
  fflush(stdout);
  dds_time_t start = dds_time(), last = 0;
  for (;;) {
    dds_waitset_wait(waitset, NULL, 0, DDS_MSECS(100));
    for (int k = 0; k < 2; k++) {
      void* samples[MAX_SAMPLES] = {NULL};
      dds_sample_info_t infos[MAX_SAMPLES];
      int n = dds_take(readers[k], samples, infos, MAX_SAMPLES, MAX_SAMPLES);
      for (int i = 0; i < n; i++) {
        if (!infos[i].valid_data) continue;
        if (k == 0) {
          printf("events %s\n", ((std_msgs_msg_dds__String_*)samples[i])->data);
        } else {
          const hri_msgs_msg_dds__IdsList_* m = samples[i];
          printf("tracked ");
          for (uint32_t j = 0; j < m->ids._length; j++) printf("%s%s", j ? "," : "", m->ids._buffer[j]);
          printf("\n");
        }
        last = dds_time();
      }
      if (n > 0) dds_return_loan(readers[k], samples, n);
    }
    fflush(stdout);
    dds_time_t now = dds_time();
    if (last && (double)(now - last) / 1e9 > idle_s) break;
    if (!last && now - start > DDS_SECS(120)) break;
  }
  dds_delete(participant);
  return 0;
}
