# expect: 4: duplicate key 'root' (first at line 2)
root:
  idle: {duration_s: 1}
root:
  idle: {duration_s: 2}
