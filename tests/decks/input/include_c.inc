print "inside c"
include include_a.inc
