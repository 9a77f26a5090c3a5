// The one source of the targets that compile the shared precompiled headers (cmake/rb5_pch.cmake).
