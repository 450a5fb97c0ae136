# Integrator plugins (rk4, dopri5), loaded with dlopen from the build's plugin folder.
foreach(t order adaptive dense landing breakpoint)
  ss_add_test(integrators_${t} SOURCES test_${t}.c integ_common.c TIMEOUT 60)
endforeach()
