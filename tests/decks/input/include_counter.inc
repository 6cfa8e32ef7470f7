print "included with k=$k"
