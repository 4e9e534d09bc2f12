#pragma once
/// @file
/// @brief The innermost message of HDF5's error stack, for the io/ error messages (internal to io/).
#include <hdf5.h>

#include <string>

namespace sph::io_detail {

/// @brief The description of the deepest HDF5 error on the current stack ("" when there is none).
inline std::string hdf5Detail() {
    std::string detail;
    H5Ewalk2(
        H5E_DEFAULT, H5E_WALK_UPWARD,
        [](unsigned, const H5E_error2_t* err, void* data) -> herr_t {
            auto* out = static_cast<std::string*>(data);
            if (out->empty() && err != nullptr && err->desc != nullptr) *out = err->desc;
            return 0;
        },
        &detail);
    return detail;
}

} // namespace sph::io_detail
