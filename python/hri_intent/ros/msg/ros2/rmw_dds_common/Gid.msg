# rmw_dds_common/Gid: an entity's DDS GUID. 16 bytes from ROS 2 Iron on; Humble
# and older hold 24 (the GUID, zero-padded): ros/dds.py makes that variant.
uint8[16] data
