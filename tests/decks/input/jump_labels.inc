print "first (skipped)"
label second
print "at second"
label third
print "at third"
