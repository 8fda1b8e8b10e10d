# libFuzzer targets (clang): configure a separate build with -DGLINT_FUZZ=ON.
foreach(target fuzz_scene fuzz_obj fuzz_render fuzz_explorer fuzz_spectral fuzz_manifest fuzz_model fuzz_model_reply fuzz_image)
  add_executable(${target} ${target}.cpp)
  target_include_directories(${target} PRIVATE ${PROJECT_SOURCE_DIR}/src)
  target_link_libraries(${target} PRIVATE glint_core glint_batch glint_models glint_web_session)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
endforeach()
