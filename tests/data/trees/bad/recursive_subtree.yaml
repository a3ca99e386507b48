# expect: 12: recursive subtree (ping -> pong -> ping)
subtrees:
  ping:
    root:
      sequence:
        memory: true
        children:
          - pong: {}
  pong:
    root:
      inverter:
        child: {ping: {}}
root:
  ping: {}
