width: 3
