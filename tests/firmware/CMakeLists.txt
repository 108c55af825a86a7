foreach(part rt cli alloc_probe loop remote telemetry config run app)
  add_subdirectory(${part})
endforeach()
