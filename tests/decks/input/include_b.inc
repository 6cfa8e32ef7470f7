print "inside b"
include include_c.inc
print "b after c"
