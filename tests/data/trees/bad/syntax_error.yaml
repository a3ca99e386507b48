# expect: 5: invalid YAML
version: 1
root:
  sequence: {memory: true, children: [
    - idle: {duration_s: 1}
