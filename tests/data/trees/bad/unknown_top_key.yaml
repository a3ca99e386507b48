# expect: 3: unknown key 'rooot' | did you mean 'root'
version: 1
rooot:
  idle: {duration_s: 1}
