foreach(part rt alloc_probe loop telemetry config run)
  add_subdirectory(${part})
endforeach()
