name: bom
robots:
	- start: [0, 0, 0]
