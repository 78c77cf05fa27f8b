# An experiment across hosts without multicast: each host binds to its own interface and lists
# every host as a peer. Copy, then set `interface` per host (or pass a Cyclone XML file).
experiment: cluster-run-1

transport:
  domain_id: 7
  interface: eth0
  peers: [10.0.0.11, 10.0.0.12, 10.0.0.13]
  max_participant_index: 32

logging:
  level: info
  dir: runs/cluster-run-1/logs
