<?xml version="1.0" encoding="UTF-8" ?>
<!-- The Fast DDS participant of every escher process (escher_ros.transport; not loaded when
     FASTRTPS_DEFAULT_PROFILES_FILE is already set): the builtin transports, shared memory and
     UDPv4, with deeper shared-memory buffers. A process sends through its own segment (default
     512 KB) and receives through a port queue (default 512 messages); a sample that finds either
     full is not delivered, and is lost if its keep-last publisher no longer holds it when the
     reader asks for it again. The bag recorder takes every topic of the graph (7 750 messages/s
     at the demo's rates, 14 700 with the ground truth at 1 kHz): with the defaults, a scheduling
     stall of a few tens of ms on a loaded machine lost samples (tools/bag_durability.py: 1832 of
     0.28 M in 20 s; 0 with this profile). 16 MB of segment is about 5 s of the comms manager's
     output, 65536 queued messages 4 s of everything the recorder takes at 14 700 messages/s.
     Shared memory is used as touched: a segment costs what is in flight, not its size. -->
<profiles xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <transport_descriptors>
    <transport_descriptor>
      <transport_id>escher_shm</transport_id>
      <type>SHM</type>
      <segment_size>16777216</segment_size>
      <port_queue_capacity>65536</port_queue_capacity>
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
