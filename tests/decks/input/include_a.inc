print "inside a"
variable froma string set-in-a
