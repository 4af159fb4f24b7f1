# Physics cross-checks against an independent library, Orocos KDL (Debian: liborocos-kdl-dev).
find_program(LBRM_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH)  # Debian's, with numpy, scipy
set(robots ${PROJECT_SOURCE_DIR}/../shared/robots)

# Chain files of two reference arms (fixture robot_chains, also for tests/bench's
# robot_dynamics_peer check): the iiwa's URDF has no masses, so its links get synthetic ones.
add_test(NAME robot.chain_iiwa14
         COMMAND ${LBRM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/urdf_chain.py
                 ${robots}/lbr_iiwa_14_r820.urdf --tip tool0 --fill-inertia 1
                 --chain ${CMAKE_CURRENT_BINARY_DIR}/iiwa14.chain)
add_test(NAME robot.chain_gen3
         COMMAND ${LBRM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/urdf_chain.py
                 ${robots}/kinova_gen3_7dof_GEN3-7DOF-NOVISION_FOR_URDF_ARM_V12.urdf
                 --chain ${CMAKE_CURRENT_BINARY_DIR}/gen3.chain)
set_tests_properties(robot.chain_iiwa14 robot.chain_gen3 PROPERTIES LABELS robot
                     FIXTURES_SETUP robot_chains TIMEOUT 60)

# MSL 4.1's RobotR3 OneAxis and FullRobot in lbr (examples/robotr3) against Dymola's reference
# results: the states counted as Dymola's, every signal of comparisonSignals.txt in csv-compare's
# 2e-3 tube (robotr3_compare.py).
set(msl_results ${PROJECT_SOURCE_DIR}/../shared/reference/msl/results)
add_test(NAME robot.robotr3_oneaxis
         COMMAND ${LBRM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/robotr3_compare.py
                 --lbrm $<TARGET_FILE:lbrm> --model ${PROJECT_SOURCE_DIR}/examples/robotr3/OneAxis.lbr
                 --lib ${PROJECT_SOURCE_DIR}/examples/robotr3 --reference ${msl_results}/OneAxis
                 --states 7 --output-interval 0.00032 --workdir ${CMAKE_CURRENT_BINARY_DIR})
add_test(NAME robot.robotr3_fullrobot
         COMMAND ${LBRM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/robotr3_compare.py
                 --lbrm $<TARGET_FILE:lbrm> --model ${PROJECT_SOURCE_DIR}/examples/robotr3/FullRobot.lbr
                 --lib ${PROJECT_SOURCE_DIR}/examples/robotr3 --reference ${msl_results}/FullRobot
                 --states 36 --output-interval 0.0004 --workdir ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(robot.robotr3_oneaxis robot.robotr3_fullrobot PROPERTIES LABELS robot TIMEOUT 300)

# Forward kinematics of each robot example four ways: the model's own Mechanics equations
# (simulated at t = 0 through the REPL), `lbrm fk`, and the IK tables of `lbrm export`
# (ik-json, ik-csv), agreeing to 1e-12 at random joint angles.
foreach(example lbr3/Lbr3Symmetric lbr3/Lbr3Asymmetric rokviss/Rokviss
                iss_inspection/IssInspection satellite_capture/SatelliteCapture robots/iiwa14
                robots/panda)
    get_filename_component(robot_name ${example} NAME)
    add_test(NAME robot.fk_consistency_${robot_name}
             COMMAND ${LBRM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_fk_consistency.py
                     $<TARGET_FILE:lbrm> ${PROJECT_SOURCE_DIR}/examples/${example}.lbr)
    set_tests_properties(robot.fk_consistency_${robot_name} PROPERTIES LABELS robot TIMEOUT 300)
endforeach()

# `lbrm parts` and `lbrm assemble`: the LBR 3 from its parts list has the stdlib Lbr3's table and
# runs; parts lists that do not fit are refused, naming the parts.
add_test(NAME robot.assemble
         COMMAND ${LBRM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_assemble.py $<TARGET_FILE:lbrm>)
set_tests_properties(robot.assemble PROPERTIES LABELS robot TIMEOUT 300)

# Optional: without KDL the cross-checks are left out; lbrm itself never needs it.
find_package(orocos_kdl CONFIG QUIET)
if(NOT orocos_kdl_FOUND)
    message(STATUS "orocos_kdl not found (Debian: liborocos-kdl-dev): robot.inverse_dynamics "
                   "is left out")
    return()
endif()

add_executable(kdl_inverse_dynamics kdl_inverse_dynamics.cpp)
target_include_directories(kdl_inverse_dynamics PRIVATE ${orocos_kdl_INCLUDE_DIRS})
target_link_libraries(kdl_inverse_dynamics PRIVATE ${orocos_kdl_LIBRARIES} Eigen3::Eigen)

add_test(NAME robot.inverse_dynamics
         COMMAND ${LBRM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_inverse_dynamics.py
                 --kdl $<TARGET_FILE:kdl_inverse_dynamics> --lbrm $<TARGET_FILE:lbrm>)
set_tests_properties(robot.inverse_dynamics PROPERTIES LABELS robot TIMEOUT 300)

# The IK's inverse dynamics (Lbrm.IK.ChainDynamics, recursive Newton-Euler as equations) of five
# robot examples against KDL's ChainIdSolver_RNE, the base reaction F_0 through six virtual
# base joints.
add_test(NAME robot.ik_chain_dynamics
         COMMAND ${LBRM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_chain_dynamics.py
                 --lbrm $<TARGET_FILE:lbrm> --kdl $<TARGET_FILE:kdl_inverse_dynamics>)
set_tests_properties(robot.ik_chain_dynamics PROPERTIES LABELS robot TIMEOUT 300)

# lbrm import of the reference URDFs (issue 8): the model checks, and the forward kinematics of
# the imported description and of the model's own equations agree with KDL's, built from the
# same file by urdf_chain.py (the iiwa and the Panda branch, so their tips are named); the
# description exported back to URDF has KDL's forward and inverse dynamics of the original.
add_executable(kdl_forward_kinematics kdl_forward_kinematics.cpp)
target_include_directories(kdl_forward_kinematics PRIVATE ${orocos_kdl_INCLUDE_DIRS})
target_link_libraries(kdl_forward_kinematics PRIVATE ${orocos_kdl_LIBRARIES} Eigen3::Eigen)
add_executable(urdf_import_fk urdf_import_fk.cpp)
target_link_libraries(urdf_import_fk PRIVATE lbrm_robot)
foreach(spec "iiwa14|lbr_iiwa_14_r820.urdf|tool0"
             "gen3|kinova_gen3_7dof_GEN3-7DOF-NOVISION_FOR_URDF_ARM_V12.urdf|"
             "panda|panda_from_pardi_trac_ik_standalone.urdf|panda_link8")
    string(REPLACE "|" ";" spec "${spec}")
    list(GET spec 0 robot_name)
    list(GET spec 1 urdf_file)
    list(GET spec 2 tip)
    set(tip_args)
    if(tip)
        set(tip_args --tip ${tip})
    endif()
    add_test(NAME robot.urdf_import_${robot_name}
             COMMAND ${LBRM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_urdf_import.py
                     --lbrm $<TARGET_FILE:lbrm> --kdl-fk $<TARGET_FILE:kdl_forward_kinematics>
                     --kdl-id $<TARGET_FILE:kdl_inverse_dynamics>
                     --import-fk $<TARGET_FILE:urdf_import_fk> --urdf ${robots}/${urdf_file}
                     ${tip_args} --workdir ${CMAKE_CURRENT_BINARY_DIR}/urdf_import)
    set_tests_properties(robot.urdf_import_${robot_name} PROPERTIES LABELS robot TIMEOUT 300)
endforeach()
add_test(NAME robot.urdf_import_cli
         COMMAND ${LBRM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_import_cli.py
                 --lbrm $<TARGET_FILE:lbrm> --robots ${robots}
                 --workdir ${CMAKE_CURRENT_BINARY_DIR}/urdf_import_cli)
set_tests_properties(robot.urdf_import_cli PROPERTIES LABELS robot TIMEOUT 60)
