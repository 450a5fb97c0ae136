# Geometry, clearance and contact (issue 4): analytic distances, STL, penalty contact.
# contact_clearance takes ~8 s CPU (depth refinements); 300 s of wall time leaves room for the
# shared, loaded build machine (it timed out at 60 s with a load average of 14 on 2 cores).
ss_add_test(contact_clearance SOURCES test_clearance.c TIMEOUT 300)
ss_add_test(contact_stl SOURCES test_stl.c TIMEOUT 60)
ss_add_test(contact_force SOURCES test_force.c TIMEOUT 120)
ss_add_test(contact_fastpaths SOURCES test_fastpaths.c TIMEOUT 120)
# contact_oracle: ~15 s CPU at its default 400 poses per class (7200 poses against the exact
# oracle of sor_exact.h); wall time on the loaded shared machine is several times that.
ss_add_test(contact_oracle SOURCES test_oracle.c TIMEOUT 1500)
# 1-D search budgets: a stopped search errs on the safe side and is counted and reported
ss_add_test(contact_search_budget SOURCES test_budget.c ${CMAKE_SOURCE_DIR}/core/src/cli/cliutil.c TIMEOUT 120)
ss_add_test(contact_pairs SOURCES test_pairs.c TIMEOUT 60)
# box against a tube, every path, against a brute force of the box surface (~0.3 s CPU)
ss_add_test(contact_box_tube SOURCES test_box_tube.c TIMEOUT 120)
# one built ssShapes shared by several geometries: each answers as one with shapes of its own
ss_add_test(contact_shared_shapes SOURCES test_shared_shapes.c TIMEOUT 120)
