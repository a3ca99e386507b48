# expect: 3: duplicate key 'duration_s' (first at line 3)
root:
  idle: {duration_s: 1, duration_s: 100}
