<?xml version="1.0" encoding="UTF-8" ?>
<!-- Fast DDS profile: shared memory only (no UDP socket at all) — what the simulator uses by default
     (`run.transport: shm`). For other DDS tools on the same host:
       FASTRTPS_DEFAULT_PROFILES_FILE=deploy/profiles/shm-only.xml  <tool> -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>shm</transport_id>
        <type>SHM</type>
        <segment_size>2097152</segment_size>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="shm_only" is_default_profile="true">
      <rtps>
        <userTransports><transport_id>shm</transport_id></userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
      </rtps>
    </participant>
  </profiles>
</dds>
