# An experiment on one machine: every process binds to loopback and finds the others through
# explicit unicast peers, so nothing needs multicast and nothing leaks onto a LAN.
experiment: local

transport:
  domain_id: 0
  cyclone_config: ""          # "" = built from the keys below; "env" = CYCLONEDDS_URI; or a file
  interface: 127.0.0.1
  peers: [127.0.0.1]
  max_participant_index: 64   # processes per host on this domain
  max_message_size: 65500     # bytes of UDP payload
  fragment_size: 64000
  whc_high: 67108864          # 64 MiB of unacknowledged data per writer before it blocks
  socket_receive_buffer: 8388608

logging:
  level: info
  dir: runs/local/logs
