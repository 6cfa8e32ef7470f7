# defines froma for lazy.in (included as ${name}.inc)
variable froma equal 1
