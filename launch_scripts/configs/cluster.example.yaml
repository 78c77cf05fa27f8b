# An experiment across hosts without multicast (docs/DEPLOYMENT.md): one file for every host.
# The hosts list is the discovery peers; `interface: auto` binds each process to the address
# its host reaches the first host from. Actors: one shard each (--id K, --set
# actor.shard_index=K), B / shard_count groups per version each.
experiment: cluster-run-1

transport:
  domain_id: 7
  hosts: [10.0.0.11, 10.0.0.12, 10.0.0.13]   # the learner's host first
  interface: auto
  max_participant_index: 32

learner:
  groups_per_step: 8

actor:
  shard_count: 2              # actors on 10.0.0.12 and 10.0.0.13
  groups_per_version: 4       # = groups_per_step / shard_count

logging:
  level: info
  dir: runs/cluster-run-1/logs
