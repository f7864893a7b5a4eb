// Error type shared by the VTK-free BundleExplorer library.
#pragma once
#include <stdexcept>
#include <string>

namespace be {

/// Thrown by every parser on bad input. The message always names the file (or "<memory>")
/// and what is wrong, so VTK wrappers can pass it straight to vtkErrorMacro.
class FormatError : public std::runtime_error {
public:
  FormatError(const std::string& file, const std::string& what)
    : std::runtime_error(file + ": " + what) {}
};

} // namespace be
