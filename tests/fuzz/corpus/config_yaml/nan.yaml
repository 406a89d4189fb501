repeat:
  candidates:
    step_s: .nan
