<?xml version='1.0'?>
<!DOCTYPE platform SYSTEM "https://simgrid.org/simgrid.dtd">
<!-- tests/smpi/platform/cluster.xml - the simulated cluster of doc/scale.md.

     128 nodes (node-0 .. node-127), 8 cores each: 8 ranks a node, up to
     1024 ranks (the host file repeats every node name 8 times).  Nodes on a
     two-level fat tree of full bisection: 8 leaf switches of 16 nodes, each
     leaf with one up-link to each of 16 top switches
     (topo_parameters "levels; down-links per switch, per level; up-links
     per level; parallel links per level").  Every link 100 Gb/s, 1 us: a
     message between nodes crosses 2 links under one leaf, 4 otherwise.
     Ranks on one node talk through the node's loopback link, set to the
     intra-node MPI bandwidth and latency measured on the machine that
     runs the simulation (tests/smpi/pingpong.c: 8 GB/s and 0.4 us between
     two local Open MPI ranks for 128 KB to 2 MB messages; doc/scale.md).
     The loopback is a fat pipe: every pair of local ranks gets it whole
     (no shared memory-bus contention is modelled).
     Core speed 1 Gflop/s with smpirun's smpi/host-speed at 1 Gflop/s:
     each computation burst takes the simulated time it took for real. -->
<platform version="4.1">
  <cluster id="cluster" prefix="node-" suffix="" radical="0-127"
           speed="1Gf" core="8"
           bw="100Gbps" lat="1us"
           topology="FAT_TREE" topo_parameters="2;16,8;1,16;1,1"
           loopback_bw="8GBps" loopback_lat="0.4us"/>
</platform>
