# expect: 3: unknown parameter 'torque' of catch | did you mean 'torque_nm'
root:
  catch: {kind: FC, torque: 0.8}
