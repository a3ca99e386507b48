# expect: 3: sequence: missing required parameter 'memory'
root:
  sequence:
    children:
      - idle: {duration_s: 1}
