plant: [1, 2
