/**
 * @class vtkLumenTrackballStyle
 * @brief The external view's trackball: drag to turn the model, flick to let it spin on.
 *
 * A left-button drag turns the camera about its focal point by the arcball rotation (Shoemake,
 * "ARCBALL", Graphics Interface 1992) that carries the pressed point of a virtual sphere under
 * the cursor to the current one, as a quaternion (Eigen). Released while still moving (a flick:
 * the last drag step less than FlickTime seconds before the release), the model keeps turning
 * about the last step's axis, each timer tick by the last step's angle times Damping, until the
 * step falls below MinimumStepAngle: the report's TrackBall behaviour. The wheel dollies.
 * Inertia() advances the inertia by one tick, so tests drive it without a clock; the interactor's
 * repeating timer calls it in a window.
 */
#ifndef vtkLumenTrackballStyle_h
#define vtkLumenTrackballStyle_h

#include <vtkInteractorStyle.h>

#include <Eigen/Geometry>

#include <functional>

class vtkLumenTrackballStyle : public vtkInteractorStyle
{
public:
  static vtkLumenTrackballStyle* New();
  vtkTypeMacro(vtkLumenTrackballStyle, vtkInteractorStyle);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /// Fraction of the angle kept from one inertia tick to the next, [0, 0.999]; default 0.95.
  vtkSetClampMacro(Damping, double, 0.0, 0.999);
  vtkGetMacro(Damping, double);
  ///@}
  ///@{
  /// The spin stops when a tick's angle falls below this (degrees, [1e-6, 10]); default 0.05.
  vtkSetClampMacro(MinimumStepAngle, double, 1e-6, 10.0);
  vtkGetMacro(MinimumStepAngle, double);
  ///@}
  ///@{
  /// A release this soon (seconds, [0, 1]) after the last drag step is a flick; default 0.1.
  vtkSetClampMacro(FlickTime, double, 0.0, 1.0);
  vtkGetMacro(FlickTime, double);
  ///@}
  ///@{
  /// Milliseconds between inertia ticks of the interactor's timer, [1, 1000]; default 16.
  vtkSetClampMacro(TickMilliseconds, int, 1, 1000);
  vtkGetMacro(TickMilliseconds, int);
  ///@}

  /// The clock flicks are timed by (seconds); default: a steady clock. Tests set their own.
  void SetClock(std::function<double()> clock) { this->Clock = std::move(clock); }

  /// True while the model spins on after a flick.
  bool IsSpinning() const { return this->Spinning; }
  /// One inertia tick: turns by the current step and damps it; stops the spin when the step is
  /// below MinimumStepAngle. Returns whether it is still spinning.
  bool Inertia();
  /// Stops the spin (a press also does).
  void StopSpin();

  void OnLeftButtonDown() override;
  void OnLeftButtonUp() override;
  void OnMouseMove() override;
  void OnMouseWheelForward() override;
  void OnMouseWheelBackward() override;
  void OnTimer() override;

protected:
  vtkLumenTrackballStyle();
  ~vtkLumenTrackballStyle() override = default;

private:
  vtkLumenTrackballStyle(const vtkLumenTrackballStyle&) = delete;
  void operator=(const vtkLumenTrackballStyle&) = delete;

  /// The point of the arcball under display position (x, y), in camera coordinates.
  Eigen::Vector3d SpherePoint(int x, int y) const;
  /// Turns the camera about its focal point by `rotation` (given in camera coordinates).
  void Turn(const Eigen::Quaterniond& rotation);
  void Dolly(double factor);

  double Damping = 0.95;
  double MinimumStepAngle = 0.05;
  double FlickTime = 0.1;
  int TickMilliseconds = 16;
  std::function<double()> Clock;

  bool Dragging = false;
  bool Spinning = false;
  int TimerId = -1;
  Eigen::Vector3d LastPoint = Eigen::Vector3d::UnitZ();
  double LastStepTime = 0.0;
  Eigen::Quaterniond Step = Eigen::Quaterniond::Identity();
};

#endif
