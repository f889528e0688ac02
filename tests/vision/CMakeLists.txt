granval_unit_test(test_vision test_calibration.cpp test_footage_integrity.cpp test_segmentation.cpp test_front_release.cpp
  test_render_extract.cpp test_learned_segmentation.cpp test_bead_renderer.cpp)
target_link_libraries(test_vision PRIVATE granval::vision)
target_compile_definitions(test_vision PRIVATE GRANVAL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The accuracy checker of the regression tests and scripts/validate-vision.sh.
add_executable(vision_accuracy vision_accuracy.cpp)
target_link_libraries(vision_accuracy PRIVATE granval::vision granval_warnings)

# Regression: the real executable renders a short clip, extracts it, and the checker scores it against the
# truth (surface RMSE <= 0.5 px, front RMSE <= 1 px, t0 within 1 frame). Small frames keep CI fast.
function(granval_vision_regression name)
  add_test(NAME vision_${name}
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/render_extract_check.sh $<TARGET_FILE:granval> $<TARGET_FILE:vision_accuracy>
            ${CMAKE_CURRENT_BINARY_DIR}/regression_${name} ${ARGN})
  set_tests_properties(vision_${name} PROPERTIES LABELS regression TIMEOUT 300)
endfunction()
granval_vision_regression(dry_right --analytic dry)
granval_vision_regression(dry_left_h264 --analytic dry --flow-direction -1 --codec h264)
granval_vision_regression(water_cloud --analytic water --cloud --noise 3 --duration 0.5)
granval_vision_regression(dry_tilt_png --analytic dry --tilt 6 --codec png --blur 1.2)
granval_vision_regression(dry_lens --analytic dry --lens-k1 -0.12 --noise 3)

# Bead-level footage (render --grains) through the learned segmentation: dry and water, both flow
# directions, 30 and 500 fps. The issue's targets (surface RMSE <= 1 px, front RMSE <= 2 px, t0 within 1
# frame) are met by t0 everywhere and by the surface of the first clip only; the limits here guard the
# figures of docs/validation.md ("Bead-level footage") against regressions.
function(granval_bead_regression name limits)
  granval_vision_regression(${name} ${ARGN})
  set_tests_properties(vision_${name} PROPERTIES ENVIRONMENT "VISION_LIMITS=${limits}")
endfunction()
set(bead_args --grains 8 --width 320 --height 200 --noise 2)
granval_bead_regression(beads_dry_right_500 "1 4.5 1" --analytic dry ${bead_args} --fps 500 --duration 0.06)
granval_bead_regression(beads_dry_left_30 "4.5 14 1" --analytic dry --flow-direction -1 ${bead_args} --fps 30)
granval_bead_regression(beads_water_left_500 "4.2 7 1" --analytic water --flow-direction -1 ${bead_args} --fps 500
  --duration 0.06 --codec h264)
granval_bead_regression(beads_water_right_30 "2.1 7.5 1" --analytic water ${bead_args} --fps 30 --duration 0.6)

add_test(NAME vision_bad_input COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/bad_input.sh $<TARGET_FILE:granval>
         ${CMAKE_CURRENT_BINARY_DIR}/regression_bad_input)
set_tests_properties(vision_bad_input PROPERTIES LABELS regression TIMEOUT 300)

# The bundled sample footage (data/footage/synthetic_dry_loose, the default job's) still extracts to its truth.
# Limits: the measured 2.63 px surface, 25.9 px front and 0.31 frame t0 RMSE (learned segmentation on 8 px beads:
# the surface reads 2-3 px high, which moves the front of the one-bead-thick tail) plus a margin of about a third.
add_test(NAME vision_sample_synthetic_dry_loose
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/extract_check.sh $<TARGET_FILE:granval> $<TARGET_FILE:vision_accuracy>
          ${CMAKE_CURRENT_BINARY_DIR}/regression_sample ${PROJECT_SOURCE_DIR}/data/footage/synthetic_dry_loose
          synthetic_dry_loose.mp4 3.5 35 1)
set_tests_properties(vision_sample_synthetic_dry_loose PROPERTIES LABELS regression TIMEOUT 300)

add_test(NAME vision_calibrate
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/calibrate_check.sh $<TARGET_FILE:granval> $<TARGET_FILE:vision_accuracy>
          ${CMAKE_CURRENT_BINARY_DIR}/regression_calibrate)
set_tests_properties(vision_calibrate PROPERTIES LABELS regression TIMEOUT 300)
