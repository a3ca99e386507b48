# expect: 3: release: missing required parameter 'kind'
root:
  release: {torque_nm: 2.5}
