<?xml version="1.0" encoding="UTF-8"?>
<!-- quadmpc "default" profile: Fast DDS's builtin transports, UDPv4 on every interface
     plus shared memory between processes of one host. Data sharing is off (the
     participants set it per endpoint: our samples are small).
     Shared-memory segments made by one user cannot be opened by another: run every
     participant as the same user, or use the loopback profile. -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <participant profile_name="quadmpc">
      <rtps>
        <useBuiltinTransports>true</useBuiltinTransports>
      </rtps>
    </participant>
  </profiles>
</dds>
