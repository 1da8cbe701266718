<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <participant profile_name="someone_else">
      <rtps><name>x</name></rtps>
    </participant>
  </profiles>
</dds>
