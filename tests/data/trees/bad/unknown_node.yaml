# expect: 7: unknown node type 'swign' | did you mean 'swing'
version: 1
root:
  sequence:
    memory: true
    children:
      - swign: {behavior: BF}
