<?xml version="1.0" encoding="UTF-8" ?>
<!-- The Fast DDS participant of every escher process (escher_ros.transport; not loaded when
     FASTRTPS_DEFAULT_PROFILES_FILE is already set): the builtin transports, shared memory and
     UDPv4, with deeper shared-memory buffers. A process sends through its own segment (default
     512 KB) and receives through a port queue (default 512 messages). The bag recorder takes every
     topic of the graph, about 14 000 messages/s at 1 kHz; with the defaults, a scheduling stall of
     a few tens of ms on a loaded machine overflowed them and DDS lost samples that a keep-last
     publisher no longer held for repair (tools/bag_durability.py: 1832 of 0.28 M lost in 20 s;
     0 with this profile). 8 MB of segment is about 1 s of the comms manager's output. -->
<profiles xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <transport_descriptors>
    <transport_descriptor>
      <transport_id>escher_shm</transport_id>
      <type>SHM</type>
      <segment_size>8388608</segment_size>
      <port_queue_capacity>16384</port_queue_capacity>
    </transport_descriptor>
    <transport_descriptor>
      <transport_id>escher_udp</transport_id>
      <type>UDPv4</type>
      <!-- as rmw_fastrtps sets it for ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST: up to 32
           participants (processes) on this host are found through the initial peers -->
      <maxInitialPeersRange>32</maxInitialPeersRange>
    </transport_descriptor>
  </transport_descriptors>
  <participant profile_name="escher" is_default_profile="true">
    <rtps>
      <userTransports>
        <transport_id>escher_shm</transport_id>
        <transport_id>escher_udp</transport_id>
      </userTransports>
      <useBuiltinTransports>false</useBuiltinTransports>
    </rtps>
  </participant>
</profiles>
