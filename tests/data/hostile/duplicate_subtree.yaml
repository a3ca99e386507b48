# expect: 5: duplicate key 'pause' (first at line 3)
subtrees:
  pause: {root: {idle: {duration_s: 1}}}
  other: {root: {success: {}}}
  pause: {root: {idle: {duration_s: 9}}}
root: {idle: {duration_s: 1.0}}
