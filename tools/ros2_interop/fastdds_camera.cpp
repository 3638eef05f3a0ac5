// A ROS 2 camera as Fast DDS makes one, for tools/run_ros2_tests.sh: publishes
// one RGB picture (a raw file of W x H x 3 bytes) as sensor_msgs/Image (rgb8) on
// rt/camera/image_raw, N times at 10 Hz with header stamps 0.1 s apart, once a
// reader has matched; reliable and volatile (ROS 2's default). Types from
// fastddsgen -typeros2 on rosidl's IDL. Loopback only: the XML profile in
// FASTRTPS_DEFAULT_PROFILES_FILE. Domain: ROS_DOMAIN_ID.
//
//   fastdds_camera PICTURE.rgb W H N
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include <chrono>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <iterator>
#include <thread>
#include <vector>

#include "sensor_msgs/msg/ImagePubSubTypes.h"

using namespace eprosima::fastdds::dds;

int main(int argc, char** argv) {
  if (argc != 5) {
    std::cerr << "usage: fastdds_camera PICTURE.rgb W H N\n";
    return 2;
  }
  std::ifstream file(argv[1], std::ios::binary);
  std::vector<uint8_t> rgb((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
  uint32_t w = std::atoi(argv[2]), h = std::atoi(argv[3]);
  int n = std::atoi(argv[4]);
  if (rgb.size() != static_cast<size_t>(w) * h * 3) {
    std::cerr << "fastdds_camera: " << argv[1] << " is not " << w << " x " << h << " x 3 bytes\n";
    return 2;
  }
  const char* domain_env = std::getenv("ROS_DOMAIN_ID");
  auto* factory = DomainParticipantFactory::get_instance();
  factory->load_profiles();
  DomainParticipant* participant =
      factory->create_participant_with_profile(domain_env ? std::atoi(domain_env) : 0, "loopback");
  if (participant == nullptr) {
    std::cerr << "fastdds_camera: no participant (is FASTRTPS_DEFAULT_PROFILES_FILE set?)\n";
    return 1;
  }
  TypeSupport type(new sensor_msgs::msg::ImagePubSubType());
  type.register_type(participant);
  Topic* topic = participant->create_topic("rt/camera/image_raw", type.get_type_name(), TOPIC_QOS_DEFAULT);
  Publisher* publisher = participant->create_publisher(PUBLISHER_QOS_DEFAULT);
  DataWriterQos wq = DATAWRITER_QOS_DEFAULT;
  wq.reliability().kind = RELIABLE_RELIABILITY_QOS;
  wq.durability().kind = VOLATILE_DURABILITY_QOS;
  wq.history().kind = KEEP_LAST_HISTORY_QOS;
  wq.history().depth = 10;
  DataWriter* writer = publisher->create_datawriter(topic, wq);
  if (writer == nullptr) {
    std::cerr << "fastdds_camera: no writer\n";
    return 1;
  }
  for (int k = 0; k < 300; k++) {  // up to 30 s for the reader
    PublicationMatchedStatus st;
    writer->get_publication_matched_status(st);
    if (st.current_count > 0) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  sensor_msgs::msg::Image img;
  img.height(h);
  img.width(w);
  img.encoding("rgb8");
  img.is_bigendian(0);
  img.step(w * 3);
  img.data(rgb);
  img.header().frame_id("camera");
  const int32_t sec0 = 1700000000;
  for (int i = 0; i < n; i++) {
    img.header().stamp().sec(sec0 + i / 10);
    img.header().stamp().nanosec(static_cast<uint32_t>(i % 10) * 100000000u);
    writer->write(&img);
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  participant->delete_contained_entities();
  factory->delete_participant(participant);
  std::cout << "published " << n << " images\n";
  return 0;
}
