print "in jump target"
