robot: imi2
controller: {name: psfb}
