# expect: 6: a node is a mapping with exactly one key
root:
  sequence:
    memory: true
    children:
      - settled
