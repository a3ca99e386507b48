# expect: 2: recursive include (recursive_include.yaml -> recursive_include.yaml)
include: [recursive_include.yaml]
root:
  idle: {duration_s: 1}
