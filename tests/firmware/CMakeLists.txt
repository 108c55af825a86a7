foreach(part rt cli alloc_probe loop telemetry config run app)
  add_subdirectory(${part})
endforeach()
