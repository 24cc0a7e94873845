/// @file packing/StateBytes.h
/// @brief The engine's state as bytes (private to src/packing): plain values appended in
/// the machine's byte order and read back in the same order, every read checked against
/// the end, so that a short or damaged state is refused, never read past.
///
/// A checkpoint is read by the binary that wrote it (io/Checkpoint.h refuses another
/// version), so the layout needs no portability across machines; it starts with a
/// format number all the same.
#pragma once

#include <vdbpack/Error.h>

#include <cstdint>
#include <cstring>
#include <string>
#include <type_traits>

namespace vdbpack::detail {

class StateWriter {
public:
    template <typename T>
    void put(const T& value)
    {
        static_assert(std::is_trivially_copyable_v<T>);
        mBytes.append(reinterpret_cast<const char*>(&value), sizeof value);
    }
    std::string& bytes() { return mBytes; }

private:
    std::string mBytes;
};

class StateReader {
public:
    explicit StateReader(const std::string& bytes) : mBytes(bytes) {}

    /// @throws PackError when fewer than sizeof(T) bytes are left
    template <typename T>
    T get()
    {
        static_assert(std::is_trivially_copyable_v<T>);
        if (mBytes.size() - mPos < sizeof(T))
            throw PackError("the engine state of the checkpoint ends early (at byte " + std::to_string(mPos) + " of " +
                            std::to_string(mBytes.size()) + ")");
        T value;
        std::memcpy(&value, mBytes.data() + mPos, sizeof value);
        mPos += sizeof value;
        return value;
    }
    /// @return true when every byte was read
    bool atEnd() const { return mPos == mBytes.size(); }

private:
    const std::string& mBytes;
    size_t mPos = 0;
};

} // namespace vdbpack::detail
