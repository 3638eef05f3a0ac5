// A ROS 2 subscriber as Fast DDS (ROS 2's default middleware) makes one, for
// tools/run_ros2_tests.sh: types from fastddsgen -typeros2 on rosidl's IDL,
// the DDS topics rt/hri_intent/events (std_msgs/String) and
// rt/humans/persons/tracked (hri_msgs/IdsList), reliable and volatile as ROS 2's
// default, every sample kept. Loopback only: the XML profile in
// FASTRTPS_DEFAULT_PROFILES_FILE (fastdds_loopback.xml). Domain: ROS_DOMAIN_ID.
//
// Prints "ready" once its readers exist, then one line per sample:
// "events <the String's data>" or "tracked <ids joined by ','>", and ends
// IDLE_S seconds after the last sample (or after 120 s with none).
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include <atomic>
#include <chrono>
#include <cstdlib>
#include <iostream>
#include <mutex>
#include <string>
#include <thread>

#include "hri_msgs/msg/IdsListPubSubTypes.h"
#include "std_msgs/msg/StringPubSubTypes.h"

using namespace eprosima::fastdds::dds;
using Clock = std::chrono::steady_clock;

static std::mutex out_lock;
static std::atomic<long long> last_ns{0};
static std::atomic<int> received{0};

static void said(const std::string& line) {
  std::lock_guard<std::mutex> g(out_lock);
  std::cout << line << '\n' << std::flush;
  last_ns = Clock::now().time_since_epoch().count();
  ++received;
}

struct EventsListener : DataReaderListener {
  void on_data_available(DataReader* reader) override {
    std_msgs::msg::String msg;
    SampleInfo info;
    while (reader->take_next_sample(&msg, &info) == ReturnCode_t::RETCODE_OK)
      if (info.valid_data) said("events " + msg.data());
  }
};

struct TrackedListener : DataReaderListener {
  void on_data_available(DataReader* reader) override {
    hri_msgs::msg::IdsList msg;
    SampleInfo info;
    while (reader->take_next_sample(&msg, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      std::string ids;
      for (const auto& id : msg.ids()) ids += (ids.empty() ? "" : ",") + id;
      said("tracked " + ids);
    }
  }
};

int main() {
  const char* domain_env = std::getenv("ROS_DOMAIN_ID");
  const char* idle_env = std::getenv("IDLE_S");
  int domain = domain_env ? std::atoi(domain_env) : 0;
  double idle_s = idle_env ? std::atof(idle_env) : 3.0;
  auto* factory = DomainParticipantFactory::get_instance();
  factory->load_profiles();  // FASTRTPS_DEFAULT_PROFILES_FILE
  // the profile "loopback" (fastdds_loopback.xml) in the domain ROS_DOMAIN_ID names
  DomainParticipant* participant = factory->create_participant_with_profile(domain, "loopback");
  if (participant == nullptr) {
    std::cerr << "fastdds_listener: no participant (is FASTRTPS_DEFAULT_PROFILES_FILE set?)\n";
    return 1;
  }
  TypeSupport string_type(new std_msgs::msg::StringPubSubType());
  TypeSupport ids_type(new hri_msgs::msg::IdsListPubSubType());
  string_type.register_type(participant);
  ids_type.register_type(participant);
  Topic* events = participant->create_topic("rt/hri_intent/events", string_type.get_type_name(), TOPIC_QOS_DEFAULT);
  Topic* tracked = participant->create_topic("rt/humans/persons/tracked", ids_type.get_type_name(), TOPIC_QOS_DEFAULT);
  Subscriber* subscriber = participant->create_subscriber(SUBSCRIBER_QOS_DEFAULT);
  DataReaderQos rq = DATAREADER_QOS_DEFAULT;
  rq.reliability().kind = RELIABLE_RELIABILITY_QOS;
  rq.durability().kind = VOLATILE_DURABILITY_QOS;
  rq.history().kind = KEEP_ALL_HISTORY_QOS;
  EventsListener events_listener;
  TrackedListener tracked_listener;
  DataReader* r1 = subscriber->create_datareader(events, rq, &events_listener);
  DataReader* r2 = subscriber->create_datareader(tracked, rq, &tracked_listener);
  if (r1 == nullptr || r2 == nullptr) {
    std::cerr << "fastdds_listener: no reader\n";
    return 1;
  }
  said("ready");
  received = 0;
  auto start = Clock::now();
  for (;;) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    auto now = Clock::now();
    double since_last = std::chrono::duration<double>(now.time_since_epoch()).count() - last_ns * 1e-9;
    if (received > 0 && since_last > idle_s) break;
    if (received == 0 && now - start > std::chrono::seconds(120)) break;
  }
  participant->delete_contained_entities();
  factory->delete_participant(participant);
  return 0;
}
