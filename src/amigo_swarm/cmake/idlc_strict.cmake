# Run idlc and fail when it reports an aggregated type without explicit extensibility (issue 8:
# every type's extensibility explicit). Usage: cmake -DIDLC=... -DOUT=dir -DIDL=file -P idlc_strict.cmake
execute_process(COMMAND "${IDLC}" -o "${OUT}" "${IDL}" RESULT_VARIABLE rc ERROR_VARIABLE err OUTPUT_VARIABLE out)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "idlc failed on ${IDL}:\n${out}${err}")
endif()
if(err MATCHES "extensibility is not explicitly set" OR out MATCHES "extensibility is not explicitly set")
  message(FATAL_ERROR "${IDL}: every type needs an explicit @final/@appendable/@mutable:\n${out}${err}")
endif()
