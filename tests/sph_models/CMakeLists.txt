# Unit tests of the physical models of libsph (constitutive laws, dilatancy, drag), without any SPH around them.
granval_unit_test(test_sph_models test_stress.cpp test_drucker_prager.cpp test_dilatancy.cpp test_darcy_drag.cpp
                  test_wall_repulsion.cpp test_side_wall_friction.cpp test_viscous_rheology.cpp)
target_link_libraries(test_sph_models PRIVATE granval::sph)
