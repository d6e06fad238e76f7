<?xml version="1.0" encoding="UTF-8" ?>
<!-- Profile `lan`: UDPv4 on ONE network interface with Fast DDS's multicast discovery (239.255.0.1:7400+)
     on that interface only, plus SHM between processes of one host (docs/deployment.md). The simulator sets
     the same in code for `--transport lan --interface eth0` (it resolves the name to the address). For another
     DDS tool, replace 192.168.1.10 with this host's address on the shared network, then
       FASTRTPS_DEFAULT_PROFILES_FILE=deploy/profiles/lan.xml  <tool>
     Use it on a network you own: every DDS participant on that segment and domain sees the run. -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>udp_lan</transport_id>
        <type>UDPv4</type>
        <!-- 127.0.0.1 too: Fast DDS reaches peers on this host's own address through loopback -->
        <interfaceWhiteList><address>192.168.1.10</address><address>127.0.0.1</address></interfaceWhiteList>
      </transport_descriptor>
      <transport_descriptor>
        <transport_id>shm_lan</transport_id>
        <type>SHM</type>
        <segment_size>8388608</segment_size>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="lan" is_default_profile="true">
      <rtps>
        <userTransports>
          <transport_id>shm_lan</transport_id>
          <transport_id>udp_lan</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
      </rtps>
    </participant>
  </profiles>
</dds>
