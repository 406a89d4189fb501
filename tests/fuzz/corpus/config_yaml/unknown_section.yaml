repaet:
  x: 1
