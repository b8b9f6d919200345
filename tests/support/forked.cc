#include "support/forked.hh"

#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>

namespace granflow::test {

int run_forked(const std::function<int()>& body, ChildExit how) {
  std::fflush(nullptr);  // nothing buffered is written twice
  const pid_t pid = fork();
  if (pid < 0) return -1;
  if (pid == 0) {
    const int code = body();
    std::fflush(nullptr);
    if (how == ChildExit::with_exit_handlers) std::exit(code);
    _exit(code);
  }
  int status = 0;
  if (waitpid(pid, &status, 0) != pid) return -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

}  // namespace granflow::test
