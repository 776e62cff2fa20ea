// vtkLumenUnfoldedView: the lumen cut open along the walk-through and laid flat
// (lumen::rendering::ComputeUnfoldedView, what `lumen render --view unfolded` writes): one row
// per path sample, one column per angle around the path. Input 0: the lumen surface (the
// textured one when a texture is given); input 1: the path (vtkLumenBSplinePath's output, with
// its frames); optional input 2: the texture image the surface's coordinates map into. Output:
// an AngleSamples x path samples image, scalars "Colour" (RGB), and per texel "HitPoint" (mm),
// "CellId" and "Distance".
//
// The image's size depends on the path's samples, so the path is brought up to date when the
// pipeline asks for the output's extent. Error policy: an empty surface or path gives an empty
// image; a path without frames, or outside the surface: vtkErrorMacro naming it, the request
// fails. SetAbortExecute(1) before an update leaves an empty image.
#ifndef vtkLumenUnfoldedView_h
#define vtkLumenUnfoldedView_h

#include "vtkLumenRenderingModule.h"

#include <vtkImageAlgorithm.h>

class vtkImageData;
class vtkPolyData;

class VTKLUMENRENDERING_EXPORT vtkLumenUnfoldedView : public vtkImageAlgorithm
{
public:
  static vtkLumenUnfoldedView* New();
  vtkTypeMacro(vtkLumenUnfoldedView, vtkImageAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /// The path (input 1) and the texture (input 2, optional).
  void SetPathConnection(vtkAlgorithmOutput* output) { this->SetInputConnection(1, output); }
  void SetPathData(vtkPolyData* path);
  void SetTextureConnection(vtkAlgorithmOutput* output) { this->SetInputConnection(2, output); }
  void SetTextureData(vtkImageData* texture);

  ///@{
  /// Columns: angle samples around the path. Default 360, range [8, 8192].
  vtkSetClampMacro(AngleSamples, int, 8, 8192);
  vtkGetMacro(AngleSamples, int);
  ///@}

  ///@{
  /// Longest ray (mm); 0: 4 times the path's largest Radius. Default 0, range [0, 1e6].
  vtkSetClampMacro(MaximumDistance, double, 0.0, 1e6);
  vtkGetMacro(MaximumDistance, double);
  ///@}

protected:
  vtkLumenUnfoldedView();
  ~vtkLumenUnfoldedView() override = default;

  int FillInputPortInformation(int port, vtkInformation* info) override;
  int RequestInformation(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  /// The texture is read whole (its extent has nothing to do with the output's).
  int RequestUpdateExtent(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  int AngleSamples = 360;
  double MaximumDistance = 0.0;

private:
  vtkLumenUnfoldedView(const vtkLumenUnfoldedView&) = delete;
  void operator=(const vtkLumenUnfoldedView&) = delete;
};

#endif
