# An experiment across hosts without multicast (docs/DEPLOYMENT.md): one file for every host.
# The hosts list is the discovery peers; `interface: auto` binds each process to the address
# its host reaches the first host from. Actors: any number, each with its own --id; the learner
# hands out each step's draws to those it hears (actor.work: demand), so they may join and leave.
experiment: cluster-run-1

transport:
  domain_id: 7
  hosts: [10.0.0.11, 10.0.0.12, 10.0.0.13]   # the learner's host first
  interface: auto
  max_participant_index: 32

learner:
  groups_per_step: 8

actor:
  work: demand

logging:
  level: info
  dir: runs/cluster-run-1/logs
