bearing: [1, 2
