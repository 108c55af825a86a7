// Placeholder so that the library has a translation unit before the first algorithm lands.
namespace bimanual {
int controlLibraryVersion() { return 1; }
}  // namespace bimanual
