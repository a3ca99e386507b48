# expect: 3: 'num_success' = True is not an integer
root:
  repeat: {num_success: yes, child: {success: {}}}
