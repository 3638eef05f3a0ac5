# What a DDS participant tells ROS 2's graph on ros_discovery_info: its nodes.
Gid gid
NodeEntitiesInfo[] node_entities_info_seq
