# expect: 2: 'version' = 2 is not allowed
version: 2
root:
  idle: {duration_s: 1}
