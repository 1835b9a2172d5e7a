<?xml version="1.0" encoding="UTF-8"?>
<!-- quadmpc "loopback" profile: UDPv4 on 127.0.0.1 only, no shared memory, no data sharing.
     Every participant stays on this machine and leaves nothing in /dev/shm.
     Used by the tests and the demo; select with profile=loopback (QUADMPC_PROFILE). -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>quadmpc_udp_loopback</transport_id>
        <type>UDPv4</type>
        <interfaceWhiteList>
          <address>127.0.0.1</address>
        </interfaceWhiteList>
      </transport_descriptor>
    </transport_descriptors>

    <participant profile_name="quadmpc">
      <rtps>
        <userTransports>
          <transport_id>quadmpc_udp_loopback</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
      </rtps>
    </participant>

    <data_writer profile_name="quadmpc_writer" is_default_profile="true">
      <qos>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
    </data_writer>
    <data_reader profile_name="quadmpc_reader" is_default_profile="true">
      <qos>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
    </data_reader>
  </profiles>
</dds>
