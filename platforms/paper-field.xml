<?xml version='1.0'?>
<!DOCTYPE platform SYSTEM "https://simgrid.org/simgrid.dtd">
<!-- The field of the paper's scenarios as a SimGrid platform: the UAV and six sensor nodes, each node
     with a dedicated IEEE 802.15.4 radio link (250 kbit/s) to the UAV. What uavsim builds in code by
     default, written out as a file to edit: change a link, add hosts for actors of your own.
     Use it with the scenario key: platform = platforms/paper-field.xml -->
<platform version="4.1">
  <zone id="field" routing="Full">
    <host id="uav" speed="1Gf"/>
    <host id="node-1" speed="1Gf"/>
    <host id="node-2" speed="1Gf"/>
    <host id="node-3" speed="1Gf"/>
    <host id="node-4" speed="1Gf"/>
    <host id="node-5" speed="1Gf"/>
    <host id="node-6" speed="1Gf"/>

    <link id="radio-1" bandwidth="250kbps" latency="0s"/>
    <link id="radio-2" bandwidth="250kbps" latency="0s"/>
    <link id="radio-3" bandwidth="250kbps" latency="0s"/>
    <link id="radio-4" bandwidth="250kbps" latency="0s"/>
    <link id="radio-5" bandwidth="250kbps" latency="0s"/>
    <link id="radio-6" bandwidth="250kbps" latency="0s"/>

    <route src="node-1" dst="uav"><link_ctn id="radio-1"/></route>
    <route src="node-2" dst="uav"><link_ctn id="radio-2"/></route>
    <route src="node-3" dst="uav"><link_ctn id="radio-3"/></route>
    <route src="node-4" dst="uav"><link_ctn id="radio-4"/></route>
    <route src="node-5" dst="uav"><link_ctn id="radio-5"/></route>
    <route src="node-6" dst="uav"><link_ctn id="radio-6"/></route>
  </zone>
</platform>
