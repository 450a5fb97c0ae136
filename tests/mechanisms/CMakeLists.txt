# Mechanism and force plugins: unit tests through the ABI (plugins dlopen'ed from the build's
# plugin folder) and end-to-end physics through the core (ssLoadScenario + ssSimulate).
ss_add_test(mechanisms_profiles SOURCES test_profiles.c TIMEOUT 60)
ss_add_test(mechanisms_e2e SOURCES test_e2e.c TIMEOUT 120)
