# expect: 2: include 'no_such_library.yaml': no such file
include: [no_such_library.yaml]
root:
  idle: {duration_s: 1}
