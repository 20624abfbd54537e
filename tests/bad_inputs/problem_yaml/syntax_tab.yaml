plant:
	A: 1
