<?xml version='1.0'?>
<!DOCTYPE platform SYSTEM "https://simgrid.org/simgrid.dtd">
<!-- tests/smpi/platform/one-node.xml - calibration: one node like the machine
     that runs the simulation (2 cores), ranks talking through the same
     loopback link as in cluster.xml (8 GB/s, 0.4 us, measured with
     tests/smpi/pingpong.c; doc/scale.md).  More ranks than cores share the
     cores' time, as oversubscribed mpiexec ranks do. -->
<platform version="4.1">
  <cluster id="one" prefix="node-" suffix="" radical="0-0"
           speed="1Gf" core="2"
           bw="100Gbps" lat="1us"
           loopback_bw="8GBps" loopback_lat="0.4us"/>
</platform>
