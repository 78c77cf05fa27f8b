# Writes IN as a C++ raw string constant lfh::kIdlText into OUT.
file(READ ${IN} text)
file(WRITE ${OUT} "// generated from lfh.idl: do not edit\n#pragma once\nnamespace lfh {\ninline constexpr const char* kIdlText = R\"lfhidl(${text})lfhidl\";\n}\n")
