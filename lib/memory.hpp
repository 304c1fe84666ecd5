// The allocator hook (iseam_set_allocator): all memory the library owns comes
// from iseam::allocate, so every container in lib/ uses Allocator<T> through
// the aliases below and every object created with new derives from Allocated.
#pragma once

#include <cstddef>
#include <new>
#include <string>
#include <vector>

namespace iseam {

// The hook's allocate/deallocate; allocate throws std::bad_alloc when the hook
// returns NULL.
void* allocate(size_t bytes);
void deallocate(void* p) noexcept;

template <class T>
struct Allocator {
    using value_type = T;
    Allocator() noexcept = default;
    template <class U>
    Allocator(const Allocator<U>&) noexcept {}
    T* allocate(size_t n) {
        if (n > size_t(-1) / sizeof(T)) throw std::bad_alloc();
        return static_cast<T*>(iseam::allocate(n * sizeof(T)));
    }
    void deallocate(T* p, size_t) noexcept { iseam::deallocate(p); }
};
template <class T, class U>
bool operator==(const Allocator<T>&, const Allocator<U>&) noexcept { return true; }
template <class T, class U>
bool operator!=(const Allocator<T>&, const Allocator<U>&) noexcept { return false; }

template <class T>
using vector = std::vector<T, Allocator<T>>;
using string = std::basic_string<char, std::char_traits<char>, Allocator<char>>;

// Base of every type the library creates with new (handles, runtimes):
// new and delete of it go through the hook.
struct Allocated {
    static void* operator new(size_t bytes) { return allocate(bytes); }
    static void operator delete(void* p) noexcept { deallocate(p); }
};

}  // namespace iseam
