# expect: 3: 'num_success' = 5.0 is not an integer
root:
  repeat: {num_success: 5.0, child: {success: {}}}
