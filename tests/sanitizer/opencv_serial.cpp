// Linked into every executable of the ThreadSanitizer build only (see the top CMakeLists.txt).
//
// OpenCV runs its parallel loops (cv::dilate, cv::resize, cv::calcOpticalFlowPyrLK, ...) on TBB
// worker threads. A cv::Mat that a worker allocates and the caller frees afterwards is reported
// as a data race: TBB hands the result back through its own atomics inside uninstrumented
// libtbb, so TSan never sees the happens-before. Suppressing those reports would need a pattern
// that matches OpenCV's allocation frames on either side and so would also hide a real race of
// two argus threads over one cv::Mat. Instead OpenCV runs serially in this build: no TBB
// workers, no false reports, and every argus thread stays fully checked. (Inside OpenCV TSan
// sees nothing either way: the library is not instrumented.) The environment cannot do this:
// OPENCV_FOR_THREADS_NUM only caps the thread count that cv::setNumThreads(-1) restores.

#include <opencv2/core/utility.hpp>

namespace {

// cv::setNumThreads(0): "OpenCV will disable threading optimizations and run all its functions
// sequentially" (OpenCV reference). Runs before main().
const bool kOpenCvSerial = [] {
  cv::setNumThreads(0);
  return true;
}();

}  // namespace
