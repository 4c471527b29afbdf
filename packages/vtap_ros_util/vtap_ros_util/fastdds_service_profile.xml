<?xml version="1.0" encoding="UTF-8"?>
<!-- Loaded by vtap's nodes (vtap_ros_util.service_profile) unless FASTRTPS_DEFAULT_PROFILES_FILE names a file of
     the user's. A service answers through its response writer only once that writer has matched the client's
     response reader; DDS discovers the two directions of a service separately, so a request can arrive first.
     rmw_fastrtps waits for that match up to the response writer's max_blocking_time (100 ms by default) and then
     drops the response ("failed to send response (timeout)"): under load, a client that wait_for_service let through
     then waits for nothing. 2 s covers discovery on a loaded machine and bounds how long a client whose reader never
     matches (incompatible QoS) holds the answering thread. -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <data_writer profile_name="service">
      <qos>
        <reliability>
          <max_blocking_time>
            <sec>2</sec>
            <nanosec>0</nanosec>
          </max_blocking_time>
        </reliability>
      </qos>
    </data_writer>
  </profiles>
</dds>
